//! `make stubs`: writes `python/irrt/_core.pyi` from what the classes and
//! functions of `irrt._core` declare (pyo3-stub-gen); `--check` instead
//! exits 1 when the committed file differs (`make stubs-check`).

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let check = std::env::args().any(|a| a == "--check");
    match run(check) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("stub_gen: {e}");
            ExitCode::from(2)
        }
    }
}

/// Whether the stub on disk is (now) the generated one.
fn run(check: bool) -> Result<bool, Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let info = _core::stub_info()?;
    let module = info.modules.get("irrt._core").ok_or("no module irrt._core in the stub information")?;
    let text = module.to_string();
    let dest = root.join("python/irrt/_core.pyi");
    if check {
        let committed = std::fs::read_to_string(&dest)?;
        if committed != text {
            eprintln!("stub_gen: {} is not the generated stub: run `make stubs`", dest.display());
            return Ok(false);
        }
        return Ok(true);
    }
    std::fs::write(&dest, text)?;
    Ok(true)
}
