//! Reading back the `replay.glb` files the tests write: the document and its buffers, as
//! `gltf::import_slice` reads a glTF binary whose buffers are its BIN chunk, without the
//! `import` feature (whose image decoders the tests never need and the build would compile).

/// The document of the glTF binary `bytes` and each of its buffers' bytes; an error for a
/// file that is not a valid glTF binary or has a buffer outside its BIN chunk.
pub fn read_glb(bytes: &[u8]) -> Result<(gltf::Document, Vec<Vec<u8>>), String> {
    let g = gltf::Gltf::from_slice(bytes).map_err(|e| e.to_string())?;
    let buffers = g
        .document
        .buffers()
        .map(|b| match b.source() {
            gltf::buffer::Source::Bin => {
                g.blob.clone().ok_or_else(|| "a buffer names a BIN chunk it lacks".to_string())
            }
            gltf::buffer::Source::Uri(uri) => Err(format!("buffer {} is outside the file: {uri}", b.index())),
        })
        .collect::<Result<_, _>>()?;
    Ok((g.document, buffers))
}
