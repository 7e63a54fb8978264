//! Raw pointers from C, checked for NULL, alignment and size before they become references.
//!
//! Inputs are copied or borrowed as shared slices; outputs are written through the raw pointer
//! (never through a `&mut` that could overlap an input the caller passed), except whole output
//! rows, which the call overwrites entirely anyway.

use core::mem::size_of;

use crate::status::WnStatus;

/// The NULL and alignment checks every pointer argument gets.
pub fn check<T>(ptr: *const T) -> Result<(), WnStatus> {
    if ptr.is_null() {
        Err(WnStatus::WnErrNull)
    } else if !ptr.is_aligned() {
        Err(WnStatus::WnErrAlign)
    } else {
        Ok(())
    }
}

/// `len` values of `T` fit in one allocation (`len * size_of::<T>() <= isize::MAX`).
fn check_len<T>(len: usize) -> Result<(), WnStatus> {
    match len.checked_mul(size_of::<T>()) {
        Some(bytes) if bytes <= isize::MAX as usize => Ok(()),
        _ => Err(WnStatus::WnErrSize),
    }
}

/// The `len` values at `ptr`, borrowed.
///
/// # Safety
/// If `ptr` is non-NULL and aligned, it must be valid for reads of `len` values of `T` that
/// nothing writes to while the returned slice lives.
pub unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> Result<&'a [T], WnStatus> {
    check(ptr)?;
    check_len::<T>(len)?;
    // SAFETY: non-NULL and aligned (checked above), `len` values fit in an allocation (checked
    // above), and the caller guarantees they are readable and not written meanwhile.
    Ok(unsafe { core::slice::from_raw_parts(ptr, len) })
}

/// The `len` values at `ptr`, borrowed mutably.
///
/// # Safety
/// If `ptr` is non-NULL and aligned, it must be valid for reads and writes of `len` values of
/// `T` that nothing else reads or writes while the returned slice lives.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize) -> Result<&'a mut [T], WnStatus> {
    check(ptr.cast_const())?;
    check_len::<T>(len)?;
    // SAFETY: non-NULL and aligned (checked above), `len` values fit in an allocation (checked
    // above), and the caller guarantees exclusive access to them.
    Ok(unsafe { core::slice::from_raw_parts_mut(ptr, len) })
}

/// The object at `ptr`, borrowed.
///
/// # Safety
/// If `ptr` is non-NULL and aligned, it must point to a live `T` that nothing writes to while
/// the reference lives.
pub unsafe fn reference<'a, T>(ptr: *const T) -> Result<&'a T, WnStatus> {
    check(ptr)?;
    // SAFETY: non-NULL and aligned (checked above); the caller guarantees a live, unaliased `T`.
    Ok(unsafe { &*ptr })
}

/// A copy of the `N` values at `ptr`.
///
/// # Safety
/// If `ptr` is non-NULL and aligned, it must be valid for reads of `N` values of `T`.
pub unsafe fn read_array<T: Copy, const N: usize>(ptr: *const T) -> Result<[T; N], WnStatus> {
    check(ptr)?;
    // SAFETY: non-NULL and aligned (checked above); the caller guarantees `N` readable values,
    // and `[T; N]` has the alignment of `T`. The copy is taken at once, so a later write
    // through an overlapping output pointer cannot change it.
    Ok(unsafe { ptr.cast::<[T; N]>().read() })
}

/// A copy of the `len <= 4` coordinates at `ptr`, in the first `len` slots.
///
/// # Safety
/// If `ptr` is non-NULL and aligned, it must be valid for reads of `len` values.
pub unsafe fn read_point(ptr: *const f64, len: usize) -> Result<[f64; 4], WnStatus> {
    let mut point = [0.0f64; 4];
    if len > point.len() {
        return Err(WnStatus::WnErrDimension);
    }
    // SAFETY: forwarded: the caller guarantees `len` readable values.
    let values = unsafe { slice(ptr, len) }?;
    point[..len].copy_from_slice(values);
    Ok(point)
}

/// A checked output pointer: `write` stores through it without forming a reference.
pub struct Out<T>(*mut T);

impl<T> Out<T> {
    /// Check `ptr` (NULL, alignment) for later writes.
    ///
    /// # Safety
    /// If `ptr` is non-NULL and aligned, it must be valid for writes of one `T` until the last
    /// `write`.
    pub unsafe fn new(ptr: *mut T) -> Result<Self, WnStatus> {
        check(ptr.cast_const())?;
        Ok(Out(ptr))
    }

    /// Store `value`.
    pub fn write(&self, value: T) {
        // SAFETY: `new` checked NULL and alignment, and its caller guaranteed validity for
        // writes. A raw write does not assert exclusive access, so an output that overlaps
        // another output of the same call is not undefined behaviour (the later write wins).
        unsafe { self.0.write(value) }
    }
}

/// A checked output array of `len` values (a gradient): written element by element.
pub struct OutArray<T> {
    ptr: *mut T,
    len: usize,
}

impl<T: Copy> OutArray<T> {
    /// Check `ptr` (NULL, alignment, size) for `len` later writes.
    ///
    /// # Safety
    /// If `ptr` is non-NULL and aligned, it must be valid for writes of `len` values of `T`
    /// until the last `write`.
    pub unsafe fn new(ptr: *mut T, len: usize) -> Result<Self, WnStatus> {
        check(ptr.cast_const())?;
        check_len::<T>(len)?;
        Ok(OutArray { ptr, len })
    }

    /// Store `values[..len]`.
    pub fn write(&self, values: &[T]) {
        for (i, &v) in values.iter().take(self.len).enumerate() {
            // SAFETY: `i < len`, and `new`'s caller guaranteed `len` writable, aligned values.
            unsafe { self.ptr.add(i).write(v) }
        }
    }
}
