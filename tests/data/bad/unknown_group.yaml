# expect: 12:16: coordinators.swing.behaviours.leg swing.group: no joint group named 'arms'
name: small
joint_groups:
  legs:
    hips: [hip_pitch_l, hip_pitch_r]
coordinators:
  swing:
    start: 0.0
    release: free hand
    behaviours:
      leg swing:
        group: arms
        knots:
          - {t: 0.0, hips: 0.0}
          - {t: 0.5, hips: 0.8}
          - {t: 1.0, hips: 0.0}
end: 1.5
