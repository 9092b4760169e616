# Ablation: the paper's fault20 scenario with the robust MRAC off (INDI alone, v = A_m x + k_g R),
# to measure what the adaptive part adds. `rotorftc paper` flies these variants too.
base: ../paper/fault20.yaml
name: fault20_indi_only
controller:
  type: indi     # the same cascade with MRAC off
