//! Speed against accuracy: ground truth, error figures, the measurement behind the charts, and
//! labelled comparison grids. Reads scenes and renderers; never changes how anything is lit.

pub mod chart;
pub mod compare;
pub mod error;
pub mod font;
pub mod hedgehog;
pub mod studies;
pub mod truth;

pub use error::{ErrorStats, measure};
pub use truth::ground_truth;
