# Ablation: the paper's fault60 scenario with the robust MRAC off (INDI alone, v = A_m x + k_g R),
# to measure what the adaptive part adds. `rotorftc paper` flies these variants too.
base: ../paper/fault60.yaml
name: fault60_indi_only
controller:
  type: indi     # the same cascade with MRAC off
