//! The nodes in dataflow order, or a cycle.

use super::PlannedNode;
use std::collections::{BTreeMap, BTreeSet};

/// Kahn's algorithm; on a cycle, returns one cycle's node ids.
pub(super) fn topo_order(nodes: &[PlannedNode]) -> Result<Vec<String>, Vec<String>> {
    let ids: BTreeSet<&str> = nodes.iter().map(|n| n.id.as_str()).collect();
    let ups = |n: &PlannedNode| -> BTreeSet<String> {
        n.inputs
            .iter()
            .map(|i| i.from_node.clone())
            .filter(|u| ids.contains(u.as_str()))
            .collect()
    };
    let mut pending: BTreeMap<String, BTreeSet<String>> =
        nodes.iter().map(|n| (n.id.clone(), ups(n))).collect();
    let mut order = Vec::new();
    while let Some(ready) = pending
        .iter()
        .find(|(_, ups)| ups.is_empty())
        .map(|(id, _)| id.clone())
    {
        pending.remove(&ready);
        for ups in pending.values_mut() {
            ups.remove(&ready);
        }
        order.push(ready);
    }
    if pending.is_empty() {
        return Ok(order);
    }
    // Walk upstream from any remaining node until a node repeats: that is a cycle.
    let mut path = vec![pending.keys().next().unwrap().clone()];
    loop {
        let last = path.last().unwrap();
        let next = pending[last].iter().next().unwrap().clone();
        if let Some(i) = path.iter().position(|p| *p == next) {
            let mut cycle: Vec<String> = path[i..].to_vec();
            cycle.reverse();
            cycle.push(cycle[0].clone());
            return Err(cycle);
        }
        path.push(next);
    }
}
