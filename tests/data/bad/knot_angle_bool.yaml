# expect: 15:28: coordinators.swing.behaviours.leg swing.knots.1.hips: angle must be a number (rad), got true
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
          - {t: 0.5, hips: true}
          - {t: 1.0, hips: 0.0}
end: 1.5
