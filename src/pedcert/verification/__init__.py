"""Closed-form verification cases of the kernel (pedcert demo, tests)."""
