# expect: 16:17: coordinators.swing.behaviours.leg swing.knots.2.t: knot times must increase (0.5 then 0.4)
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
          - {t: 0.5, hips: 0.8}
          - {t: 0.4, hips: 0.0}
end: 1.5
