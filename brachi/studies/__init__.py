"""Studies over many learn runs: learners compared on one scenario, robustness sweeps."""
