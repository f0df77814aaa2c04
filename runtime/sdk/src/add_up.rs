//! Counts that add up across frames and sequences (TP / FP / FN, sums of errors, whole
//! structs of them): [`add_up!`](crate::add_up) writes a struct's field-by-field `add`.

/// A value that adds another of its kind into itself.
pub trait AddUp {
    fn add_up(&mut self, other: &Self);
}

macro_rules! add_up_numbers {
    ($($t:ty),+) => {
        $(impl AddUp for $t {
            fn add_up(&mut self, other: &Self) {
                *self += *other;
            }
        })+
    };
}

add_up_numbers!(u32, u64, usize, f64);

/// `add_up!(Counts { tp, fp, fn_ })` writes `Counts::add(&mut self, o: &Counts)`, which
/// adds every field of `o` into `self` (numbers with `+=`, nested structs with their own
/// `add`), and [`AddUp`] for `Counts`, so it can nest in another such struct. The list
/// must name every field: a field added to the struct but not to the list does not
/// compile.
#[macro_export]
macro_rules! add_up {
    ($ty:ident { $($field:ident),+ $(,)? }) => {
        impl $ty {
            /// Adds `o` into `self`, field by field.
            pub fn add(&mut self, o: &$ty) {
                let $ty { $($field),+ } = o;
                $($crate::add_up::AddUp::add_up(&mut self.$field, $field);)+
            }
        }

        impl $crate::add_up::AddUp for $ty {
            fn add_up(&mut self, other: &Self) {
                self.add(other);
            }
        }
    };
}

#[cfg(test)]
mod tests {
    #[derive(Debug, Default, PartialEq)]
    struct Inner {
        n: u64,
        sum: f64,
    }
    crate::add_up!(Inner { n, sum });

    #[derive(Debug, Default, PartialEq)]
    struct Outer {
        frames: usize,
        inner: Inner,
    }
    crate::add_up!(Outer { frames, inner });

    #[test]
    fn adds_every_field_and_nested_structs() {
        let mut a = Outer {
            frames: 1,
            inner: Inner { n: 2, sum: 0.5 },
        };
        a.add(&Outer {
            frames: 3,
            inner: Inner { n: 4, sum: 0.25 },
        });
        assert_eq!(
            a,
            Outer {
                frames: 4,
                inner: Inner { n: 6, sum: 0.75 },
            }
        );
    }
}
