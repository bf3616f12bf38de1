//! The default tip of a chain: the arm's tool frame, never a gripper finger.
//!
//! Every command that takes `--tip` uses [`choose_tip`] when it is not
//! given (validate's round trip, fk, ik, dynamics, workspace, plan, report,
//! diff), and says which link it chose and by which rule.

use std::fmt;

use crate::model::{Coordinate, JointType, Model};

/// The default tip below a base, and the rule that chose it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TipChoice {
    /// Index in [`Model::links`].
    pub link: usize,
    /// Why this link.
    pub rule: TipRule,
}

/// How [`choose_tip`] chose.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TipRule {
    /// A link named like a tool frame (`tool0`, `flange`, `tcp`,
    /// `end_effector`, ...), fixed after the last arm joint.
    ToolFrame,
    /// No tool frame: the end of the longest chain, with the links a
    /// gripper's joints move left out.
    LongestChain {
        /// Gripper joints below the base (0: no gripper).
        gripper_joints: usize,
    },
}

impl fmt::Display for TipRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TipRule::ToolFrame => {
                f.write_str("tool frame: named like one, after the last arm joint")
            }
            TipRule::LongestChain { gripper_joints: 0 } => f.write_str("end of the longest chain"),
            TipRule::LongestChain { gripper_joints } => write!(
                f,
                "end of the longest chain, leaving out the links {gripper_joints} gripper joint{} move",
                if *gripper_joints == 1 { "" } else { "s" }
            ),
        }
    }
}

/// Last name components (after a `_`, `/` or `-` separator,
/// case-insensitive) that name a tool frame, the most specific first: a TCP
/// before the flange it is fixed to.
const TOOL_FRAME_NAMES: &[&str] = &[
    "hand_tcp",
    "tcp",
    "tcp_link",
    "tool_frame",
    "tool0",
    "ee_gripper_link",
    "tool",
    "tool_link",
    "end_effector",
    "end_effector_link",
    "endeffector",
    "eef",
    "eef_link",
    "ee",
    "ee_link",
    "flange",
];

/// Where `name` ranks among tool frame names (`TOOL_FRAME_NAMES`, 0 the
/// most specific), alone or after a prefix ending in `_`, `/` or `-`
/// (`fr3_hand_tcp`, `vx300s/ee_gripper_link`, `left_tool0`); None when it
/// names none.
pub fn tool_frame_rank(name: &str) -> Option<usize> {
    let name = name.to_ascii_lowercase();
    TOOL_FRAME_NAMES.iter().position(|t| {
        name == *t
            || name
                .strip_suffix(t)
                .is_some_and(|prefix| prefix.ends_with(['_', '/', '-']))
    })
}

/// The joints of grippers: joints of a `<mimic>` relation (follower or
/// leader) and prismatic joints two or more to a parent link, as parallel
/// fingers are, that end the tree: below them move only other such
/// joints. A mimic pair inside an arm (with arm joints below it) and an end
/// prismatic joint alone on its link (a gantry's last axis) are no
/// gripper's.
pub fn gripper_joints(model: &Model) -> Vec<bool> {
    let mut candidate = vec![false; model.joints.len()];
    let mut leaders = std::collections::BTreeSet::new();
    for (j, joint) in model.joints.iter().enumerate() {
        if let Coordinate::Mimic { leader, .. } = joint.coordinate {
            candidate[j] = true;
            leaders.insert(leader);
        }
    }
    for (j, joint) in model.joints.iter().enumerate() {
        if let Coordinate::Independent(i) = joint.coordinate
            && leaders.contains(&i)
        {
            candidate[j] = true;
        }
    }
    for children in &model.child_joints {
        let prismatic: Vec<usize> = children
            .iter()
            .copied()
            .filter(|&j| model.joints[j].joint_type == JointType::Prismatic)
            .collect();
        if prismatic.len() >= 2 {
            for j in prismatic {
                candidate[j] = true;
            }
        }
    }
    let others_below = moving_below(model, &candidate);
    (0..model.joints.len())
        .map(|j| candidate[j] && !others_below[model.joints[j].child_link])
        .collect()
}

/// For each link: whether a moving joint that `skip` does not mark lies
/// anywhere below it.
fn moving_below(model: &Model, skip: &[bool]) -> Vec<bool> {
    let mut below = vec![false; model.links.len()];
    // Children before parents: reverse of a depth-first order from the root.
    let mut order = Vec::with_capacity(model.links.len());
    let mut stack = vec![model.root_link];
    while let Some(link) = stack.pop() {
        order.push(link);
        stack.extend(
            model.child_joints[link]
                .iter()
                .map(|&j| model.joints[j].child_link),
        );
    }
    for &link in order.iter().rev() {
        below[link] = model.child_joints[link].iter().any(|&j| {
            (model.joints[j].joint_type.is_moving() && !skip[j])
                || below[model.joints[j].child_link]
        });
    }
    below
}

/// The default tip below `base`. Links a gripper joint moves
/// ([`gripper_joints`]) are never chosen. Among the others: a link named
/// like a tool frame ([`tool_frame_rank`]) with no arm joint below it, the
/// one with the most moving joints on its path (then the most specific
/// name, a leaf before an inner link, the fewest joints, the smallest
/// name); else
/// the link ending the longest chain once the gripper's links are left
/// out (most moving joints, then most joints, then the smallest name).
/// `base` itself when nothing lies below it.
pub fn choose_tip(model: &Model, base: usize) -> TipChoice {
    let gripper = gripper_joints(model);
    // Arm joints below a link: the moving joints no gripper owns.
    let moves_below = moving_below(model, &gripper);
    // (link, moving joints on its path, joints on its path), for the links
    // below `base` that no gripper joint moves.
    let mut reached: Vec<(usize, usize, usize)> = Vec::new();
    let mut left_out = 0;
    let mut stack = vec![(base, 0usize, 0usize, false)];
    while let Some((link, moving, depth, in_gripper)) = stack.pop() {
        if !in_gripper {
            reached.push((link, moving, depth));
        }
        for &j in &model.child_joints[link] {
            left_out += usize::from(gripper[j]);
            let m = usize::from(model.joints[j].joint_type.is_moving());
            let child = model.joints[j].child_link;
            stack.push((child, moving + m, depth + 1, in_gripper || gripper[j]));
        }
    }
    let name = |l: usize| model.links[l].name.as_str();
    // An end of the tree once the gripper's joints are cut.
    let is_end = |l: usize| model.child_joints[l].iter().all(|&j| gripper[j]);
    let tool = reached
        .iter()
        .filter(|&&(l, _, _)| l != base && !moves_below[l])
        .filter_map(|&(l, moving, depth)| Some((l, moving, depth, tool_frame_rank(name(l))?)))
        .max_by(|a, b| {
            let key = |&(l, moving, depth, rank): &(usize, usize, usize, usize)| {
                (
                    moving,
                    std::cmp::Reverse(rank),
                    is_end(l),
                    std::cmp::Reverse(depth),
                    std::cmp::Reverse(name(l)),
                )
            };
            key(a).cmp(&key(b))
        });
    if let Some((link, ..)) = tool {
        return TipChoice {
            link,
            rule: TipRule::ToolFrame,
        };
    }
    let link = reached
        .iter()
        .filter(|&&(l, _, _)| is_end(l))
        .max_by(|a, b| {
            (a.1, a.2, std::cmp::Reverse(name(a.0))).cmp(&(b.1, b.2, std::cmp::Reverse(name(b.0))))
        })
        .map_or(base, |&(l, _, _)| l);
    TipChoice {
        link,
        rule: TipRule::LongestChain {
            gripper_joints: left_out,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{BuildOptions, Document};
    use crate::source::Source;

    fn model(body: &str) -> Model {
        let text = format!("<robot name=\"r\">{body}</robot>");
        let doc = Document::parse(Source::new(std::path::Path::new("r.urdf"), text)).unwrap();
        Model::build(&doc, &BuildOptions::default()).unwrap()
    }

    fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
        format!(
            "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>{extra}</joint>"
        )
    }

    fn links(names: &[&str]) -> String {
        names
            .iter()
            .map(|n| format!("<link name=\"{n}\"/>"))
            .collect()
    }

    fn tip(m: &Model) -> (&str, TipRule) {
        let c = choose_tip(m, m.root_link);
        (m.links[c.link].name.as_str(), c.rule)
    }

    /// An arm with a parallel gripper: hand -> two prismatic fingers (one
    /// a mimic), and a TCP fixed to the hand.
    fn arm_with_gripper(tcp: bool) -> Model {
        let mut body = links(&["base", "l1", "l2", "hand", "left_finger", "right_finger"]);
        body += &joint("j1", "revolute", "base", "l1", "");
        body += &joint("j2", "revolute", "l1", "l2", "");
        body += &joint("hand_joint", "fixed", "l2", "hand", "");
        body += &joint("finger1", "prismatic", "hand", "left_finger", "");
        body += &joint(
            "finger2",
            "prismatic",
            "hand",
            "right_finger",
            "<mimic joint=\"finger1\"/>",
        );
        if tcp {
            body += &links(&["arm_hand_tcp"]);
            body += &joint("tcp_joint", "fixed", "hand", "arm_hand_tcp", "");
        }
        model(&body)
    }

    #[test]
    fn the_tool_frame_wins_over_a_longer_finger_chain() {
        let m = arm_with_gripper(true);
        assert_eq!(tip(&m), ("arm_hand_tcp", TipRule::ToolFrame));
    }

    #[test]
    fn without_a_tool_frame_the_hand_is_the_tip_not_a_finger() {
        let m = arm_with_gripper(false);
        assert_eq!(
            tip(&m),
            ("hand", TipRule::LongestChain { gripper_joints: 2 })
        );
    }

    #[test]
    fn a_gantry_last_prismatic_axis_is_not_a_gripper() {
        let mut body = links(&["base", "x", "y", "z"]);
        body += &joint("jx", "prismatic", "base", "x", "");
        body += &joint("jy", "prismatic", "x", "y", "");
        body += &joint("jz", "prismatic", "y", "z", "");
        let m = model(&body);
        assert_eq!(tip(&m), ("z", TipRule::LongestChain { gripper_joints: 0 }));
    }

    #[test]
    fn a_revolute_mimic_gripper_is_left_out_and_its_leader_too() {
        let mut body = links(&["base", "l1", "flange", "knuckle", "inner"]);
        body += &joint("j1", "revolute", "base", "l1", "");
        body += &joint("f", "fixed", "l1", "flange", "");
        body += &joint("finger_joint", "revolute", "flange", "knuckle", "");
        body += &joint(
            "inner_joint",
            "revolute",
            "knuckle",
            "inner",
            "<mimic joint=\"finger_joint\"/>",
        );
        let m = model(&body);
        assert_eq!(tip(&m), ("flange", TipRule::ToolFrame));
        let g = gripper_joints(&m);
        let name = |j: usize| m.joints[j].name.as_str();
        let marked: Vec<&str> = (0..m.joints.len()).filter(|&j| g[j]).map(name).collect();
        assert_eq!(marked, ["finger_joint", "inner_joint"]);
    }

    #[test]
    fn a_tool_frame_before_a_moving_joint_is_not_the_tip() {
        // `tool` here is a link moved further by j2: not after the last joint.
        let mut body = links(&["base", "tool", "l2"]);
        body += &joint("j1", "revolute", "base", "tool", "");
        body += &joint("j2", "revolute", "tool", "l2", "");
        let m = model(&body);
        assert_eq!(tip(&m), ("l2", TipRule::LongestChain { gripper_joints: 0 }));
    }

    #[test]
    fn tool_frame_names_match_after_a_prefix_only() {
        for n in [
            "tool0",
            "fr3_hand_tcp",
            "vx300s/ee_gripper_link",
            "left_TOOL0",
            "end_effector_link",
            "flange",
        ] {
            assert!(tool_frame_rank(n).is_some(), "{n}");
        }
        for n in ["knee", "stool", "fr3_leftfinger", "toolbox", "base_link"] {
            assert_eq!(tool_frame_rank(n), None, "{n}");
        }
        // UR's tool0 before its older ee_link, both fixed to wrist_3_link.
        assert!(tool_frame_rank("tool0") < tool_frame_rank("ee_link"));
    }
}
