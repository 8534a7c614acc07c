//! A [`Workspace`] behind a lock, for row producers: [`crate::rows::Constraint::rows`] takes
//! `&self`, and the rows must not allocate per grid point. The lock is uncontended in the
//! solver (rows are built on one thread); a second thread that finds it taken gets a fresh
//! workspace instead of waiting.

use std::sync::{Arc, Mutex, TryLockError};

use super::model::{RobotModel, Workspace};

/// A model and a reusable workspace for it.
#[derive(Debug)]
pub(crate) struct SharedModel {
    pub(crate) model: Arc<RobotModel>,
    ws: Mutex<Workspace>,
}

impl Clone for SharedModel {
    fn clone(&self) -> Self {
        Self::new(self.model.clone())
    }
}

impl SharedModel {
    pub(crate) fn new(model: Arc<RobotModel>) -> Self {
        let ws = Mutex::new(model.workspace());
        Self { model, ws }
    }

    /// Runs `f` with the model and a workspace.
    pub(crate) fn with<T>(&self, f: impl FnOnce(&RobotModel, &mut Workspace) -> T) -> T {
        match self.ws.try_lock() {
            Ok(mut ws) => f(&self.model, &mut ws),
            Err(TryLockError::Poisoned(p)) => f(&self.model, &mut p.into_inner()),
            Err(TryLockError::WouldBlock) => f(&self.model, &mut self.model.workspace()),
        }
    }
}
