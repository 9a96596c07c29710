# Benchmarks of the allocator library; filled in by its issue.
