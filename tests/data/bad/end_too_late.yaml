# expect: 16:6: end: must be less than or equal to 60, got 1000000.0
name: long
joint_groups:
  legs:
    hips: [hip_pitch_l, hip_pitch_r]
coordinators:
  swing:
    start: 0.0
    release: free hand
    behaviours:
      leg swing:
        group: legs
        knots:
          - {t: 0.0, hips: 0.0}
          - {t: 1.0, hips: 0.8}
end: 1e6
