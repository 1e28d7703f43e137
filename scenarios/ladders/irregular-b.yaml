# Another irregular ladder, for `brachi replay RUN_DIR --ladder scenarios/ladders/irregular-b.yaml`:
# a run learned on scenarios/irregular.yaml crosses it with its learned moves picked by hand,
# gap and rise, and no new trials. Ten bars, gaps 0.34-0.46 m, rises and drops up to 0.08 m.
description: the bars of scenarios/irregular.yaml's ladder in another order and at other heights
ladder:
  bars:                     # bar axes (m) in travel order
    - {y: 0.00, z: 2.00}
    - {y: 0.40, z: 2.00}    # the first move is overhand.yaml's
    - {y: 0.82, z: 1.96}    # gap 0.42, drop 0.04
    - {y: 1.18, z: 2.02}    # gap 0.36, rise +0.06
    - {y: 1.62, z: 2.06}    # gap 0.44, rise +0.04
    - {y: 2.00, z: 2.00}    # gap 0.38, drop 0.06
    - {y: 2.46, z: 2.04}    # gap 0.46, rise +0.04
    - {y: 2.80, z: 1.98}    # gap 0.34, drop 0.06
    - {y: 3.18, z: 2.06}    # gap 0.38, rise +0.08
    - {y: 3.56, z: 2.00}    # gap 0.38, drop 0.06
  radius: 0.015             # m
  start: 0
