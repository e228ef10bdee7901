//! `hydromuscle-testbed list`: the scenarios of a folder.

use crate::error::{Result, TestbedError};
use crate::scenario;

/// Prints the scenarios of `dir` (default: [`scenario::scenario_dirs`]): name, file,
/// description; `run` takes either the name or the file.
pub fn list(dir: Option<std::path::PathBuf>) -> Result<()> {
    let dirs = match dir {
        Some(d) => vec![d],
        None => {
            let d = scenario::scenario_dirs();
            if d.is_empty() {
                return Err(TestbedError::Io {
                    path: "scenarios".into(),
                    source: std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        format!(
                            "no scenarios folder here, and the shipped one ({}) is gone: \
                             give the folder",
                            scenario::SHIPPED_SCENARIOS
                        ),
                    ),
                });
            }
            d.into_iter().take(1).collect()
        }
    };
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    for d in dirs {
        let mut text = format!("# {} (`run NAME` or `run FILE`)\n", d.display());
        for f in scenario::list(&d)? {
            match scenario::Scenario::from_file(&f) {
                Ok(s) => text.push_str(&format!("{:28} {}\n", s.name, s.description)),
                Err(e) => text.push_str(&format!("{:28} INVALID: {e}\n", f.display())),
            }
        }
        // a closed pipe (`list | head`) is not an error
        if let Err(e) = out.write_all(text.as_bytes())
            && e.kind() != std::io::ErrorKind::BrokenPipe
        {
            return Err(TestbedError::write(std::path::Path::new("stdout"))(e));
        }
    }
    Ok(())
}
