# expect: 3:11: posture.elbw_l: unknown joint 'elbw_l' (did you mean 'elbow_l'?)
name: small
posture: {elbw_l: 0.1}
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
          - {t: 0.5, hips: 0.8}
          - {t: 1.0, hips: 0.0}
end: 1.5
