"""Experiments: trials, campaigns, metrics, reports and plots."""
