//! Packs the FMU archive.

use std::fs::{self, File};
use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

/// Writes the FMU at `fmu`: model description, shared library, documentation.
pub fn write_fmu(fmu: &Path, library: &Path) -> Result<()> {
    let binary = fs::read(library).with_context(|| format!("reading {}", library.display()))?;
    let entries: [(String, Vec<u8>); 3] = [
        (
            "modelDescription.xml".to_string(),
            model_description::model_description_xml().into_bytes(),
        ),
        (
            format!("binaries/linux64/{}.so", activearm::MODEL_IDENTIFIER),
            binary,
        ),
        (
            "documentation/index.html".to_string(),
            model_description::documentation_html().into_bytes(),
        ),
    ];
    if let Some(directory) = fmu.parent() {
        fs::create_dir_all(directory)
            .with_context(|| format!("creating {}", directory.display()))?;
    }
    let partial = fmu.with_extension("fmu.partial");
    let file = File::create(&partial).with_context(|| format!("creating {}", partial.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (name, content) in &entries {
        zip.start_file(name.as_str(), options)
            .with_context(|| format!("adding {name}"))?;
        zip.write_all(content)
            .with_context(|| format!("writing {name}"))?;
    }
    zip.finish().context("finishing the archive")?;
    fs::rename(&partial, fmu)
        .with_context(|| format!("moving the archive to {}", fmu.display()))?;
    Ok(())
}
