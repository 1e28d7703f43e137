# expect: 3:18: tracker.noise: non-finite number '.nan' is not allowed
name: nan
tracker: {noise: .nan}
