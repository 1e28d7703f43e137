# expect: 18:12: coordinators.second.start: coordinators must start in increasing time order (0.0 then 0.0)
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
          - {t: 1.0, hips: 0.0}
  second:
    start: 0.0
    behaviours:
      again: {group: legs, knots: [{t: 0, hips: 0}, {t: 1, hips: 0}]}
end: 1.5
