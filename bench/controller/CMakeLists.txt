# Benchmarks of the controller library; filled in by its issue.
