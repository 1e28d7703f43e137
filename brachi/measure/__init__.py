"""Measuring a trial: the 60 Hz marker tracker and the performance indices."""
