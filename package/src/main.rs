//! `cargo run --release -p package`: builds the model library in release mode
//! and packs target/fmu/ActiveArm.fmu.

mod archive;
mod build;

use anyhow::Result;

fn main() -> Result<()> {
    let workspace = build::workspace_root();
    let target = build::target_dir(&workspace)?;
    let library = build::build_library(&workspace, &target)?;
    let fmu = target
        .join("fmu")
        .join(format!("{}.fmu", activearm::MODEL_IDENTIFIER));
    archive::write_fmu(&fmu, &library)?;
    let size = std::fs::metadata(&fmu)?.len();
    println!("wrote {} ({size} bytes)", fmu.display());
    Ok(())
}
