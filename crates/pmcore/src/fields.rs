//! Fields: what acts on each particle by itself, not through a partner.
//!
//! A field is either a one-body force `f_i = m_i a(x_i, t)` (a [`crate::ForceTerm`] of
//! its own) or a prescribed motion of the particles (a [`crate::Modifier`]). It has no
//! range, so it needs no neighbour list, and no pair virial: it adds nothing to the
//! virial pressure (`W = sum_{i<j} r_ij . f_ij` sums pairs only), and a pressure measured
//! while it acts is that of the pair forces alone. A force field that is the gradient of
//! a potential reports that potential as its energy on observed steps.
//!
//! - [`body`]: [`BodyForce`], a uniform acceleration on chosen species (gravity, the drive
//!   of channel flows).
//! - [`cosine`]: [`CosineForce`], the periodic-Poiseuille drive `f_x = m A cos(2 pi z / L)`
//!   and the shear viscosity `eta = rho A / (k^2 U)` from the flow it sets up.
//! - [`strain`]: [`StrainField`], a periodic straining field holding a drop deformed until
//!   a time (review fig. 9).
//! - [`deform`]: [`Deform`], a one-shot constant-volume stretch of a drop, and
//!   [`drop_centre`].

pub mod body;
pub mod cosine;
pub mod deform;
pub mod strain;

pub use body::BodyForce;
pub use cosine::CosineForce;
pub use deform::{Deform, drop_centre};
pub use strain::StrainField;
