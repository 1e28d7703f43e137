# expect: 19:16: coordinators.swing.behaviours.knee lift.group: joint 'hip_pitch_l' would be driven by both leg swing.hips and knee lift.hip in coordinator 'swing'
name: small
joint_groups:
  legs:
    hips: [hip_pitch_l, hip_pitch_r]
  left hip: {hip: [hip_pitch_l]}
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
      knee lift:
        group: left hip
        knots: [{t: 0, hip: 0}, {t: 1, hip: 0.1}]
end: 1.5
