# Every rotor, losses 0 to 1, several onset times: the fault-tolerance envelope by rotor and onset.
# 4 rotors x 21 losses x 4 onsets x 2 winds x 3 seeds = 2016 flights of 40 s.
#   rotorftc campaign campaigns/all_rotors.yaml --out out/all_rotors
name: all_rotors
base: ../scenarios/paper/fault50.yaml
seed: 11
seeds: 3
grid:
  faults.0.rotor: [1, 2, 3, 4]
  faults.0.loss: {from: 0.0, to: 1.0, step: 0.05}
  faults.0.t_start_s: [5, 10, 20, 30]
  wind.dryden.enabled: [false, true]
