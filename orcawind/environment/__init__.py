"""The environment the bodies and turbines are in: waves (and, in libfast, the wind)."""
