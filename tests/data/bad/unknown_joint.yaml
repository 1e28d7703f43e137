# expect: 5:25: joint_groups.legs.hips.1: unknown joint 'hip_pich_r' (did you mean 'hip_pitch_r'?)
name: small
joint_groups:
  legs:
    hips: [hip_pitch_l, hip_pich_r]
coordinators:
  swing:
    start: 0.0
    release: free hand
    behaviours:
      leg swing:
        group: legs
        knots:
          - {t: 0.0, hips: 0.0}
          - {t: 0.5, hips: 0.8}
          - {t: 1.0, hips: 0.0}
end: 1.5
