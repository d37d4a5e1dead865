//! The registry: a mechanism from its serialised [`Design`], a built-in
//! ([`crate::robots::BUILTINS`]) or a described one
//! ([`crate::described`]). It sits above both, so that neither names the
//! other's way back (`scripts/check-rings`).

use crate::error::InputError;
use crate::mechanism::{Design, Mechanism};

impl Design {
    /// The mechanism this design describes, by the registry.
    ///
    /// # Errors
    /// An unknown mechanism or a bad design.
    pub fn build(&self) -> Result<Box<dyn Mechanism>, InputError> {
        if self.id == crate::described::DESIGN_ID {
            return crate::described::from_design(&self.value);
        }
        (crate::robots::builtin(&self.id)?.from_design)(&self.value)
    }
}
