"""The trial engine: one trial (coefficients in, result out) and continuous locomotion."""
