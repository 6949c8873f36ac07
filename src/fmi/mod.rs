//! The FMI 2.0 Co-Simulation C API (to be written).
