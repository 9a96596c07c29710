# Benchmarks of the estimator library; filled in by its issue.
