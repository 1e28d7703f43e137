# expect: 15:28: coordinators.swing.behaviours.leg swing.knots.1.hips: angle 2.5 rad is outside the range of joint 'hip_pitch_l' [-1, 2.2] rad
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
        group: legs
        knots:
          - {t: 0.0, hips: 0.0}
          - {t: 0.5, hips: 2.5}
          - {t: 1.0, hips: 0.0}
end: 1.5
