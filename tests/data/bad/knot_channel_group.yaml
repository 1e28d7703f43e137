# expect: 14:11: coordinators.swing.behaviours.leg swing.knots: channels ['hip'] do not match group 'legs' channels ['hips']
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
          - {t: 0.0, hip: 0.0}
          - {t: 0.5, hip: 0.8}
          - {t: 1.0, hip: 0.0}
end: 1.5
