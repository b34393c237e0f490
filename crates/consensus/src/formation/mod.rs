//! Two-time-scale formation control (Chapter 5.2).
