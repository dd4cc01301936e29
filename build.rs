//! Compiles `proto/*.proto` with protox (pure Rust, no protoc) into the
//! prost structs (`$OUT_DIR/rubsim.rs`, `$OUT_DIR/foxglove.rs`) and the
//! descriptor set the recording writer embeds as schema data
//! (`$OUT_DIR/descriptors.bin`): one source for both, so they cannot drift.
//! The embedded set carries no source info (comments, spans), so it is
//! small and depends only on the schemas.

use std::path::PathBuf;

use prost::Message;

const FILES: [&str; 2] = ["rubsim/recording.proto", "foxglove/Log.proto"];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=proto");
    let out = PathBuf::from(std::env::var("OUT_DIR")?);
    let compile = |source_info: bool| {
        protox::Compiler::new(["proto"]).map(|mut c| {
            c.include_imports(true).include_source_info(source_info);
            c
        })
    };
    let mut embedded = compile(false)?;
    embedded.open_files(FILES)?;
    std::fs::write(
        out.join("descriptors.bin"),
        embedded.file_descriptor_set().encode_to_vec(),
    )?;
    let mut documented = compile(true)?;
    documented.open_files(FILES)?;
    prost_build::Config::new()
        .enable_type_names()
        .compile_fds(documented.file_descriptor_set())?;
    Ok(())
}
