"""Benchmarks (``make bench``): speed targets as ratios against a baseline in the same run."""
