# a --params file (as tuned.yaml) with a key the scenario does not have
"leader.tracking.k1": 2.0
"leader.trackin.k2": 30.0
