"""Low-level joint control: the SEA motor controller of paper 003 eq. 5."""
