# expect: 3:19: posture.knee_l: angle -1 rad is outside the range of joint 'knee_l' [-0.05, 2.3] rad
name: small
posture: {knee_l: -1}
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
