"""Software-in-the-loop controller testing: faults, requirements and verdicts, the harness."""
