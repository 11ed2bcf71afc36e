//! What a call answers with: the JSON response and, when asked for, the scene of it.

use super::error::Error;

/// What a call answers with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// The JSON response alone.
    Json,
    /// The response and its scene (`.glb`, [`crate::wire::scene`]).
    Glb,
}

impl Form {
    /// The scene `write` makes, when this form asks for one; a failure to write it is
    /// ours, never the request's, and comes back as its message.
    pub(crate) fn scene(
        self,
        write: impl FnOnce() -> Result<Vec<u8>, String>,
    ) -> Result<Option<Vec<u8>>, String> {
        match self {
            Form::Json => Ok(None),
            Form::Glb => write()
                .map(Some)
                .map_err(|e| format!("writing the scene: {e}")),
        }
    }
}

/// A call's answer: the JSON response and, when asked for, its scene.
pub struct Answer {
    /// The response, JSON.
    pub json: Vec<u8>,
    /// The `.glb` of its scene ([`Form::Glb`]).
    pub scene: Option<Vec<u8>>,
}

impl Answer {
    /// The body of `form`: the scene when it was asked for, else the JSON.
    pub fn body(self, form: Form) -> Vec<u8> {
        match (form, self.scene) {
            (Form::Glb, Some(scene)) => scene,
            _ => self.json,
        }
    }
}

/// `value` as JSON; failing is ours, never the request's.
pub(crate) fn to_json<T: serde::Serialize>(value: &T) -> Result<Vec<u8>, Error> {
    serde_json::to_vec(value).map_err(|e| Error::Internal(format!("serialising a response: {e}")))
}
