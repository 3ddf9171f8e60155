//! The Gauss–Seidel order: a topological sort of the FMUs by their
//! connections (an edge from the FMU of an output to the FMU of the input it
//! feeds). In FMI 2.0 Co-Simulation every output is available at every
//! communication point, so a cycle does not make the step unsolvable, only
//! the order ambiguous: a cycle is reported with the FMUs on it, and the
//! system file breaks it by declaring `order`.

/// A cycle of FMU indices (the first repeated at the end), if any; else the
/// order, ties broken by file order.
pub fn topological_order(n: usize, edges: &[(usize, usize)]) -> Result<Vec<usize>, Vec<usize>> {
    let mut indegree = vec![0usize; n];
    let mut next: Vec<Vec<usize>> = vec![Vec::new(); n];
    for &(a, b) in edges {
        if a != b && !next[a].contains(&b) {
            next[a].push(b);
            indegree[b] += 1;
        }
    }
    let mut order = Vec::with_capacity(n);
    let mut done = vec![false; n];
    while order.len() < n {
        let Some(i) = (0..n).find(|&i| !done[i] && indegree[i] == 0) else {
            return Err(find_cycle(n, &next, &done));
        };
        done[i] = true;
        order.push(i);
        for &j in &next[i] {
            indegree[j] -= 1;
        }
    }
    Ok(order)
}

/// A cycle among the nodes left. Each of them has a predecessor left (its
/// indegree is not 0), so walking to predecessors must repeat a node; the
/// walk's loop, reversed, is a cycle along the connections.
fn find_cycle(n: usize, next: &[Vec<usize>], done: &[bool]) -> Vec<usize> {
    let start = (0..n).find(|&i| !done[i]).unwrap_or(0);
    let mut seen = vec![usize::MAX; n];
    let mut path = Vec::new();
    let mut at = start;
    while seen[at] == usize::MAX {
        seen[at] = path.len();
        path.push(at);
        match (0..n).find(|&p| !done[p] && next[p].contains(&at)) {
            Some(p) => at = p,
            None => return path,
        }
    }
    let mut cycle: Vec<usize> = path[seen[at]..].to_vec();
    cycle.reverse();
    // Start the cycle at its smallest index, for a stable message.
    let k = (0..cycle.len()).min_by_key(|&k| cycle[k]).unwrap_or(0);
    cycle.rotate_left(k);
    cycle.push(cycle[0]);
    cycle
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_is_sorted_and_a_cycle_is_named() {
        // 2 -> 0 -> 1, and 3 alone.
        assert_eq!(
            topological_order(4, &[(0, 1), (2, 0)]),
            Ok(vec![2, 0, 1, 3])
        );
        // 0 -> 1 -> 2 -> 1, 2 -> 3: the cycle is 1, 2.
        let e = topological_order(4, &[(0, 1), (1, 2), (2, 1), (2, 3)]).unwrap_err();
        assert_eq!(e, vec![1, 2, 1]);
        // Self-connections do not order anything.
        assert_eq!(topological_order(2, &[(0, 0), (0, 1)]), Ok(vec![0, 1]));
    }
}
