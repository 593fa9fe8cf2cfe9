"""Benchmarks measured in one run: simulator and learner throughput, JIT compile times."""
