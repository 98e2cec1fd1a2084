"""Diagnosis of the running nodes beyond /diagnostics: what stalls a process (stall_sampler)."""
