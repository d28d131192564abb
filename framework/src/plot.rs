//! Small PNG plots for benchmarks (placeholder until the bench lands).
