# expect: 10:16: coordinators.locomotion.behaviours.leg stretch.onset: onset 7.5 s lies outside the window of coordinator 'locomotion' (0.04 to 1.96 s from its start): Eq. 2 would clamp it; set `onset:` inside
extends: ../../../behaviours/overhand.yaml
coordinators:
  locomotion:
    behaviours:
      leg stretch:
        group: legs
        amplitude: [r3]
        timing: t3
        onset: 7.5
        knots: [{t: 0, hip_pitch: 0.278, knee: 0}, {t: 2, hip_pitch: 0.278, knee: 0}]
