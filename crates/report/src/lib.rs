//! Figures and progress for the `morph` command line and the workspace's examples.
//!
//! ```
//! use morph_report::{line_plot, Series};
//! let path = std::env::temp_dir().join("morph_report_doc.png");
//! let parabola = Series { label: "y = x²".into(), points: (0..20).map(|i| (i as f64, (i * i) as f64)).collect(), dashed: false };
//! line_plot(&path, "a parabola", "x", "y", &[parabola], false)?;
//! assert!(std::fs::metadata(&path)?.len() > 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod plot;
mod progress;

pub use plot::{line_plot, time_coloured_plot, Series, TimedSeries};
pub use progress::progress_bar;
