//! Maneuvers (Eq. 1 ramps, C-start), guidance laws and networks.
