//! FMI 2.0 Co-Simulation export of the biofish vehicle. Glue only: the physics
//! lives in the `biofish` library.
