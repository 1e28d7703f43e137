# expect: 5:3: joint_groups.legs-1: 'legs-1' is not a valid name (letters, digits, '_' and spaces, not starting with a digit)
# expect: 13:16: coordinators.swing.behaviours.leg swing.group: 'legs-1' is not a valid name (letters, digits, '_' and spaces, not starting with a digit)
name: small
joint_groups:
  legs-1:
    hips: [hip_pitch_l, hip_pitch_r]
coordinators:
  swing:
    start: 0.0
    release: free hand
    behaviours:
      leg swing:
        group: legs-1
        knots:
          - {t: 0.0, hips: 0.0}
          - {t: 0.5, hips: 0.8}
          - {t: 1.0, hips: 0.0}
end: 1.5
