//! A user's rapier hooks beside Vermis's: the ground hooks turn
//! spike–ground contacts into ratchets first, then the user's hooks see
//! every pair, theirs included, as rapier hands it over.
//!
//! Rapier calls a hook only for the colliders whose `ActiveHooks` ask for
//! it: a user's collider that wants its contacts filtered or modified sets
//! those flags itself, as with any rapier hook.

use std::sync::Arc;

use rapier2d::prelude::*;

use super::ground::GroundHooks;

/// A user's hooks, shared by the worlds they are installed in.
pub type UserHooks = Arc<dyn PhysicsHooks + Send + Sync>;

/// Vermis's ground hooks, then the user's.
pub struct ChainedHooks<'a> {
    /// Vermis's hooks: the ground laws.
    pub ground: &'a GroundHooks,
    /// The user's, run after them.
    pub user: &'a (dyn PhysicsHooks + Send + Sync),
}

impl PhysicsHooks for ChainedHooks<'_> {
    /// The ground hooks filter nothing: the user's decide.
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        self.user.filter_contact_pair(context)
    }

    fn filter_intersection_pair(&self, context: &PairFilterContext) -> bool {
        self.user.filter_intersection_pair(context)
    }

    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        self.ground.modify_solver_contacts(context);
        self.user.modify_solver_contacts(context);
    }
}
