//! shading-explorer: the Phong and modified Phong (Blinn) lighting models of the lecture, on
//! spheres and Utah teapots. Data flows one way: scene → geometry + uniforms → renderer → pixels.

pub mod analysis;
pub mod app;
pub mod cli;
pub mod geometry;
pub mod io;
pub mod math;
pub mod render;
pub mod report;
pub mod scene;
pub mod shading;
