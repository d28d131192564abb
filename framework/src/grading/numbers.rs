//! A record's numbers from the values a probe computes: one spelling for the
//! flattening every lab's probes need.

use glam::{DVec3, Mat4, Vec2, Vec3, Vec4};

/// A value as a record keeps it: its numbers in order (a vector's components,
/// a matrix's columns one after the other, a pair's two values in turn).
pub trait Numbers {
    fn push_to(&self, out: &mut Vec<f32>);
}

impl Numbers for f32 {
    fn push_to(&self, out: &mut Vec<f32>) {
        out.push(*self);
    }
}

/// glam's vectors and matrices, by the array of their numbers in GL's order.
macro_rules! by_array {
    ($($t:ty => $array:ident),* $(,)?) => {$(
        impl Numbers for $t {
            fn push_to(&self, out: &mut Vec<f32>) {
                out.extend(self.$array());
            }
        }
    )*};
}

by_array!(Vec2 => to_array, Vec3 => to_array, Vec4 => to_array, Mat4 => to_cols_array);

/// A truth in f64 rounded to the f32 a record holds.
impl Numbers for DVec3 {
    fn push_to(&self, out: &mut Vec<f32>) {
        out.extend(self.as_vec3().to_array());
    }
}

impl<A: Numbers, B: Numbers> Numbers for (A, B) {
    fn push_to(&self, out: &mut Vec<f32>) {
        self.0.push_to(out);
        self.1.push_to(out);
    }
}

impl<T: Numbers, const N: usize> Numbers for [T; N] {
    fn push_to(&self, out: &mut Vec<f32>) {
        self.iter().for_each(|x| x.push_to(out));
    }
}

/// The numbers of `values`, one after the other.
pub fn flat<T: Numbers>(values: impl IntoIterator<Item = T>) -> Vec<f32> {
    let mut out = vec![];
    values.into_iter().for_each(|v| v.push_to(&mut out));
    out
}

/// `values` (a multiple of `width` of them) as a picture whose each pixel holds
/// one f32's four bytes: how a record keeps a large table of floats exactly
/// (a PNG loses nothing), NaN and all.
pub fn floats_image(values: &[f32], width: u32) -> image::RgbaImage {
    let height = (values.len() as u32).div_ceil(width.max(1));
    let mut bytes: Vec<u8> = values
        .iter()
        .flat_map(|v| v.to_bits().to_le_bytes())
        .collect();
    bytes.resize((width * height * 4) as usize, 0);
    image::RgbaImage::from_raw(width, height, bytes).expect("sized")
}

/// The floats of a [`floats_image`], pixel after pixel.
pub fn image_floats(img: &image::RgbaImage) -> Vec<f32> {
    img.pixels()
        .map(|p| f32::from_bits(u32::from_le_bytes(p.0)))
        .collect()
}
