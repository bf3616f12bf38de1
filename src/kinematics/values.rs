//! A chain's coordinates from joint values given by name (a file, flags):
//! the model's rules for values (`model::values`) applied to one chain.

use super::Chain;
use crate::model::Model;
use crate::model::values::{ValuesError, neutral};

impl Chain {
    /// The chain's coordinates from values by joint name. Coordinates
    /// without a value are held at [`neutral`] and listed (as indices of
    /// the chain's `q`) in the second result; mimic joints of the chain
    /// given a value must agree with their leader within 1e-9.
    pub fn q_from_names(
        &self,
        model: &Model,
        value: impl Fn(&str) -> Option<f64>,
    ) -> Result<(Vec<f64>, Vec<usize>), ValuesError> {
        let mut held = Vec::new();
        let q: Vec<f64> = self
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, &k)| {
                value(&model.joints[model.coordinates[k]].name).unwrap_or_else(|| {
                    held.push(i);
                    neutral(model, k)
                })
            })
            .collect();
        let local = |k: usize| self.coordinates.binary_search(&k).unwrap_or(0);
        model.check_mimics(&q, self.path_joints.clone(), &value, local, true)?;
        Ok((q, held))
    }
}

#[cfg(test)]
mod tests {
    use crate::kinematics::Chain;
    use crate::model::values::ValuesError;
    use crate::model::values::tests::{ARM, model};

    #[test]
    fn named_values_give_the_chain_coordinates() {
        let m = model(ARM);
        let get = |pairs: &'static [(&'static str, f64)]| {
            move |n: &str| pairs.iter().find(|(k, _)| *k == n).map(|(_, v)| *v)
        };
        let c = Chain::select(&m, Some("a"), Some("c")).unwrap();
        assert_eq!(
            c.q_from_names(&m, get(&[("j1", 0.3)])).unwrap(),
            (vec![0.3], vec![])
        );
        // Not given: held at 0, and listed.
        assert_eq!(
            c.q_from_names(&m, get(&[("slide", 0.3)])).unwrap(),
            (vec![0.0], vec![0])
        );
        // The follower given, the leader held: they must still agree.
        let e = c.q_from_names(&m, get(&[("j2", 0.3)])).unwrap_err();
        assert!(
            matches!(&e, ValuesError::Mimic { leader, .. } if leader == "j1"),
            "{e}"
        );
    }
}
