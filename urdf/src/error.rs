//! Why an import was refused, as one line naming the file and the element.

use std::fmt;

/// Why a URDF (or its meshes, or its SRDF) could not be imported. `Display` gives one line
/// that names the file and the element: `FILE: ELEMENT: PROBLEM`.
///
/// ```
/// use armflow_urdf::ImportError;
/// let e = ImportError::new("arm.urdf", "joint `elbow`", "a prismatic joint inside the chain");
/// assert_eq!(e.to_string(), "arm.urdf: joint `elbow`: a prismatic joint inside the chain");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImportError {
    /// The file the problem is in (the URDF, a mesh, the SRDF), as given.
    pub file: String,
    /// Where in it: ``joint `elbow` ``, ``link `base` collision 0``, `--base-link`.
    pub element: String,
    /// What is wrong, on one line.
    pub problem: String,
}

impl ImportError {
    /// An error in `file` at `element`.
    pub fn new(
        file: impl Into<String>,
        element: impl Into<String>,
        problem: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            element: element.into(),
            problem: one_line(&problem.into()),
        }
    }
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.file, self.element, self.problem)
    }
}

impl std::error::Error for ImportError {}

/// `s` with its line breaks folded into spaces.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
