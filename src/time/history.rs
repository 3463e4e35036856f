//! Memory histories (placeholder).
