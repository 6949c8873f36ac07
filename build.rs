//! Derives the model's GUID from the variable declaration and the version.

use std::env;
use std::fs;

fn main() {
    let mut identity = Vec::new();
    for file in [
        "src/variables.rs",
        "src/model/parameters.rs",
        "src/model/inputs.rs",
        "src/model/state.rs",
    ] {
        println!("cargo:rerun-if-changed={file}");
        identity.extend(fs::read(file).expect("interface source readable"));
    }
    identity.extend(env::var("CARGO_PKG_VERSION").unwrap().into_bytes());
    let guid = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, &identity);
    println!("cargo:rustc-env=ACTIVEARM_GUID={{{guid}}}");
}
