# Ablation: the paper's healthy scenario with the robust MRAC off (INDI alone, v = A_m x + k_g R),
# to measure what the adaptive part adds. `rotorftc paper` flies these variants too.
base: ../paper/healthy.yaml
name: healthy_indi_only
controller:
  type: indi     # the same cascade with MRAC off
