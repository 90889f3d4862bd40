//! What the loaders accept: every number of an input file finite and in range, and the sizes
//! that bound the work a file can ask for. A file beyond them is bad input (an error naming
//! the file, the field and its line), never a computation that overflows, allocates without
//! bound or runs for days.
//!
//! - Every number written in a scene, hand, object or contacts file (TOML), of every field,
//!   is finite and at most [`MAX_NUMBER`] in magnitude, in the file's own units. No grasp
//!   needs more (10⁹ mm is 1000 km, 10⁹ N is the weight of a 100,000 t ship), and every
//!   product the computation forms stays finite: a moment r × f is at most 10¹⁸ (10²¹ for a
//!   hand in m in a scene in mm), a part's volume at most 10³⁶.
//! - The same holds for every wrench a task yields (a formula's value at each sample, a
//!   table's entries).
//! - Sizes: at most [`MAX_SAMPLES`] samples per trajectory task, [`MAX_PLACEMENTS`]
//!   placements in a scene, [`MAX_EDGES`] edges of a linearised cone.

/// The largest magnitude of any number in an input file (and of any task wrench's
/// component).
pub const MAX_NUMBER: f64 = 1e9;

/// The most samples a trajectory task may have.
pub const MAX_SAMPLES: usize = 1_000_000;

/// The most placements (over every placement set) a scene may have.
pub const MAX_PLACEMENTS: usize = 1_000_000;

/// The most edges of a linearised friction cone (the LP has one column per edge and contact).
pub const MAX_EDGES: usize = 1024;
