"""Flutter tooling: monolithic reference, damping estimation, sweeps and plots (docs/flutter.md)."""
