"""Paper 004: biped posture control with optimal force distribution (Fujimoto and
Kawamura, AMC 1998) on a 21 kg position-controlled biped standing under a disturbance."""
