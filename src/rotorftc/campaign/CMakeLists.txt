# Campaigns: many runs of one base scenario over a grid and/or random samples of scenario keys,
# in parallel, resumable, sharded; runs.csv, summary.md and figures.
rotorftc_module(NAME campaign
  SOURCES campaign.cpp campaign_dir.cpp sampler.cpp runs_table.cpp executor.cpp progress.cpp summary.cpp merge.cpp xy_plot.cpp
  DEPS rotorftc::scenario rotorftc::report rotorftc::viewer Threads::Threads)
