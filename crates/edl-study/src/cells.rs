//! The metric cells of a table's runs: in memory for a small study, in a scratch file for a
//! large one.
//!
//! A run's summary flattens to about 150 metrics, so its cells alone take about 1.2 KB: a
//! million-run study would hold 1.2 GB of them. When a table is made for more cells than
//! [`SPILL_ABOVE_BYTES`], its cells go to an anonymous scratch file ([`tempfile::tempfile`]:
//! removed by the system when the file is closed, also when the process dies) in blocks of
//! runs: the cells of [`BLOCK_BYTES`] worth of runs are gathered in memory (one column per
//! metric) and written, column after column, when the block is full. Only the last, partial
//! block stays in memory. What a study holds per run is then its index, inputs, warning count
//! and status ([`crate::columns`]); the cells are read back when they are asked for:
//! - a column (`MetricCells::column`) is read block by block, one contiguous segment per
//!   block (the statistics, sensitivity and plots ask for whole columns);
//! - a cell (`MetricCells::cell`, a [`crate::table::Row`]'s value) from a cached block: the
//!   [`CACHED_BLOCKS`] blocks last used are kept decoded, so that visiting the runs in order
//!   reads each block once, also when several outputs are written at once, each visiting the
//!   runs in order on its own thread (one cached block would be read again at every switch).
//!
//! The cells are written as the little-endian bytes of their bits and read back to the same
//! bits: a spilled table equals (bit for bit) the table kept in memory, which the tests check.
//! A block that cannot be written (a full disk) is kept in memory, with every block after it:
//! the study then holds what it would without a scratch file, and its results do not change.
//! Reading a block back from the scratch file this process wrote and holds open does not fail
//! short of a failing disk or operating system; if it does, the study stops with the error
//! (a panic naming the scratch file's error), since no result could be trusted after it.
//!
//! Extra metrics (a column added while the table is filled, `MetricCells::add_column`) are
//! absent in the blocks written before they appeared: a block records how many columns it
//! holds. The order of the columns (`MetricCells::reorder`) is a map from the table's column
//! to the stored one, so that no block is rewritten.

use std::borrow::Cow;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom, Write};
use std::sync::Mutex;

use crate::columns::ABSENT;

/// A table made for more metric cells than this (in bytes) keeps them in a scratch file.
pub const SPILL_ABOVE_BYTES: usize = 64 << 20;

/// The bytes of metric cells gathered before a block is written.
pub const BLOCK_BYTES: usize = 1 << 20;

/// The blocks kept decoded for cell reads (the least recently used one gives way).
pub const CACHED_BLOCKS: usize = 8;

/// Cells per run of a block: f64 bits as 8 little-endian bytes.
const CELL_BYTES: usize = std::mem::size_of::<f64>();

/// The metric cells of a table (see the module docs).
#[derive(Debug)]
pub(crate) struct MetricCells {
    /// Runs per written block.
    block_runs: usize,
    /// Whether full blocks are written (false in memory, and after a write failed).
    writes: bool,
    /// The cells of the runs from `tail_start` on, one column per stored metric.
    tail: Vec<Vec<f64>>,
    /// The position of the first run of `tail`.
    tail_start: usize,
    /// Number of runs.
    runs: usize,
    /// The stored column of each of the table's columns.
    order: Vec<usize>,
    /// The blocks written, when any.
    spill: Option<Spill>,
}

/// The scratch file and what it holds.
#[derive(Debug)]
struct Spill {
    file: Mutex<File>,
    /// Byte offset and number of columns of each written block (every block holds
    /// `block_runs` runs; block b holds the runs `b·block_runs ..`).
    blocks: Vec<(u64, usize)>,
    /// The end of the written bytes.
    end: u64,
    /// The blocks used last, decoded column after column: (block, last use, cells).
    cache: Mutex<Vec<(usize, u64, Vec<f64>)>>,
    /// The count of cell reads from blocks (the clock of `cache`'s last uses).
    uses: std::sync::atomic::AtomicU64,
}

impl MetricCells {
    /// Cells for `metrics` columns and `capacity` runs: in memory, or in a scratch file when
    /// they would take more than [`SPILL_ABOVE_BYTES`].
    pub(crate) fn with_capacity(metrics: usize, capacity: usize) -> Self {
        let bytes = capacity.saturating_mul(metrics).saturating_mul(CELL_BYTES);
        if bytes > SPILL_ABOVE_BYTES {
            let block_runs = (BLOCK_BYTES / (metrics.max(1) * CELL_BYTES)).max(1);
            Self::spilling(metrics, block_runs)
        } else {
            Self::empty(metrics, capacity)
        }
    }

    /// Cells written in blocks of `block_runs` runs (no scratch file if none can be made:
    /// then in memory).
    pub(crate) fn spilling(metrics: usize, block_runs: usize) -> Self {
        let mut cells = Self::empty(metrics, block_runs);
        cells.block_runs = block_runs.max(1);
        cells.spill = tempfile::tempfile().ok().map(|file| Spill {
            file: Mutex::new(file),
            blocks: Vec::new(),
            end: 0,
            cache: Mutex::new(Vec::new()),
            uses: std::sync::atomic::AtomicU64::new(0),
        });
        cells.writes = cells.spill.is_some();
        cells
    }

    fn empty(metrics: usize, capacity: usize) -> Self {
        MetricCells {
            block_runs: capacity.max(1),
            writes: false,
            tail: (0..metrics).map(|_| Vec::with_capacity(capacity)).collect(),
            tail_start: 0,
            runs: 0,
            order: (0..metrics).collect(),
            spill: None,
        }
    }

    /// Number of runs.
    pub(crate) fn len(&self) -> usize {
        self.runs
    }

    /// Number of columns.
    pub(crate) fn metrics(&self) -> usize {
        self.order.len()
    }

    /// Appends a run: `values` fill the first columns, every other column gets [`ABSENT`].
    /// Columns are in their stored order while the table is filled ([`Self::reorder`] comes
    /// after the last run).
    pub(crate) fn push(&mut self, values: &[f64]) {
        if self.writes && self.runs - self.tail_start >= self.block_runs {
            self.write_block();
        }
        for (k, column) in self.tail.iter_mut().enumerate() {
            column.push(values.get(k).copied().unwrap_or(ABSENT));
        }
        self.runs += 1;
    }

    /// Writes the full tail as a block; when it cannot, keeps every block from here on in
    /// memory.
    fn write_block(&mut self) {
        let Some(spill) = self.spill.as_mut() else {
            self.writes = false;
            return;
        };
        let runs = self.block_runs;
        let mut bytes = Vec::with_capacity(self.tail.len() * runs * CELL_BYTES);
        for column in &self.tail {
            bytes.extend(column.iter().flat_map(|x| x.to_bits().to_le_bytes()));
        }
        let file = spill.file.get_mut().unwrap_or_else(|e| e.into_inner());
        let written = file
            .seek(SeekFrom::Start(spill.end))
            .and_then(|_| file.write_all(&bytes));
        if written.is_err() {
            self.writes = false;
            return;
        }
        spill.blocks.push((spill.end, self.tail.len()));
        spill.end += bytes.len() as u64;
        self.tail_start += runs;
        for column in &mut self.tail {
            column.clear();
        }
    }

    /// Adds a column, absent in every run so far, with room for `capacity` runs.
    pub(crate) fn add_column(&mut self, capacity: usize) {
        let held = self.len() - self.tail_start;
        let room = if self.writes {
            self.block_runs
        } else {
            capacity.saturating_sub(self.tail_start)
        };
        let mut column = Vec::with_capacity(room.max(held));
        column.resize(held, ABSENT);
        self.order.push(self.tail.len());
        self.tail.push(column);
    }

    /// Sets column `k` of the last run.
    pub(crate) fn set_last(&mut self, k: usize, value: f64) {
        if let Some(cell) = self.tail[self.order[k]].last_mut() {
            *cell = value;
        }
    }

    /// Reorders the columns from `start` on: column `start + j` becomes the one at
    /// `start + order[j]` before.
    pub(crate) fn reorder(&mut self, start: usize, order: &[usize]) {
        let moved: Vec<usize> = order
            .iter()
            .filter_map(|&j| self.order.get(start + j).copied())
            .collect();
        self.order.truncate(start);
        self.order.extend(moved);
    }

    /// Column `k` of run `position`.
    pub(crate) fn cell(&self, position: usize, k: usize) -> f64 {
        let stored = self.order[k];
        if position >= self.tail_start {
            return self.tail[stored][position - self.tail_start];
        }
        // Runs before the tail are in written blocks: a scratch file exists.
        let Some(spill) = &self.spill else {
            return ABSENT;
        };
        let (block, row) = (position / self.block_runs, position % self.block_runs);
        let columns = spill.blocks[block].1;
        if stored >= columns {
            return ABSENT;
        }
        let now = spill
            .uses
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut cache = spill.cache.lock().unwrap_or_else(|e| e.into_inner());
        let slot = match cache.iter().position(|(b, _, _)| *b == block) {
            Some(slot) => slot,
            None => {
                let cells = spill.read(spill.blocks[block].0, columns * self.block_runs);
                if cache.len() < CACHED_BLOCKS {
                    cache.push((block, now, cells));
                    cache.len() - 1
                } else {
                    let oldest = (0..cache.len()).min_by_key(|&i| cache[i].1).unwrap_or(0);
                    cache[oldest] = (block, now, cells);
                    oldest
                }
            }
        };
        cache[slot].1 = now;
        cache[slot].2[stored * self.block_runs + row]
    }

    /// Column `k` of every run (borrowed when no block was written).
    pub(crate) fn column(&self, k: usize) -> Cow<'_, [f64]> {
        let stored = self.order[k];
        let Some(spill) = self.spill.as_ref().filter(|s| !s.blocks.is_empty()) else {
            return Cow::Borrowed(&self.tail[stored]);
        };
        let mut column = Vec::with_capacity(self.len());
        for &(offset, columns) in &spill.blocks {
            if stored < columns {
                let segment = offset + (stored * self.block_runs * CELL_BYTES) as u64;
                column.extend(spill.read(segment, self.block_runs));
            } else {
                column.resize(column.len() + self.block_runs, ABSENT);
            }
        }
        column.extend_from_slice(&self.tail[stored]);
        Cow::Owned(column)
    }

    /// The heap bytes held (capacities: what the allocator gave; the scratch file is not
    /// memory).
    pub(crate) fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        let cached = self.spill.as_ref().map_or(0, |s| {
            let cache = s.cache.lock().unwrap_or_else(|e| e.into_inner());
            s.blocks.capacity() * size_of::<(u64, usize)>()
                + cache
                    .iter()
                    .map(|(_, _, c)| c.capacity() * CELL_BYTES)
                    .sum::<usize>()
        });
        self.tail.capacity() * size_of::<Vec<f64>>()
            + self
                .tail
                .iter()
                .map(|c| c.capacity() * CELL_BYTES)
                .sum::<usize>()
            + self.order.capacity() * size_of::<usize>()
            + cached
    }

    /// Whether any block went to the scratch file.
    #[cfg(test)]
    fn is_spilled(&self) -> bool {
        self.spill.as_ref().is_some_and(|s| !s.blocks.is_empty())
    }
}

impl Spill {
    /// `count` cells from byte `offset` of the scratch file.
    fn read(&self, offset: u64, count: usize) -> Vec<f64> {
        let mut bytes = vec![0u8; count * CELL_BYTES];
        let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        if let Err(e) = file
            .seek(SeekFrom::Start(offset))
            .and_then(|_| file.read_exact(&mut bytes))
        {
            panic!("the study's scratch file of metric cells could not be read back: {e}");
        }
        bytes
            .chunks_exact(CELL_BYTES)
            .map(|b| f64::from_bits(u64::from_le_bytes(b.try_into().unwrap_or_default())))
            .collect()
    }
}

impl Default for MetricCells {
    fn default() -> Self {
        Self::empty(0, 0)
    }
}

/// A copy holds its cells in memory (the scratch file stays with the original).
impl Clone for MetricCells {
    fn clone(&self) -> Self {
        let len = self.len();
        let mut copy = Self::empty(0, len);
        copy.tail = (0..self.metrics())
            .map(|k| self.column(k).into_owned())
            .collect();
        copy.order = (0..self.metrics()).collect();
        copy.runs = len;
        copy
    }
}

/// Cells compare by their bits ([`ABSENT`] equals itself), whatever their storage.
impl PartialEq for MetricCells {
    fn eq(&self, other: &Self) -> bool {
        self.len() == other.len()
            && self.metrics() == other.metrics()
            && (0..self.metrics()).all(|k| {
                let (a, b) = (self.column(k), other.column(k));
                a.iter()
                    .zip(b.iter())
                    .all(|(x, y)| x.to_bits() == y.to_bits())
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::columns::is_absent;

    /// Fills `cells` with `runs` runs of `metrics` values (run i, metric k: a value from both),
    /// adding an extra column at run `extra_at` that only the runs from there on set.
    fn fill(cells: &mut MetricCells, runs: usize, metrics: usize, extra_at: usize) {
        for i in 0..runs {
            if i == extra_at {
                cells.add_column(runs);
            }
            let values: Vec<f64> = (0..metrics)
                .map(|k| {
                    if (i + k) % 7 == 0 {
                        ABSENT
                    } else {
                        (i as f64).sqrt() * (k as f64 + 0.1)
                    }
                })
                .collect();
            cells.push(&values);
            if i >= extra_at {
                cells.set_last(metrics, -(i as f64) / 3.0);
            }
        }
    }

    #[test]
    fn spilled_cells_equal_the_cells_kept_in_memory_bit_for_bit() {
        let (runs, metrics, extra_at) = (4000, 5, 333);
        let mut memory = MetricCells::with_capacity(metrics, runs);
        let mut spilled = MetricCells::spilling(metrics, 64);
        fill(&mut memory, runs, metrics, extra_at);
        fill(&mut spilled, runs, metrics, extra_at);
        for cells in [&mut memory, &mut spilled] {
            cells.reorder(metrics - 2, &[2, 0, 1]);
        }
        assert!(spilled.is_spilled() && !memory.is_spilled());
        assert_eq!(spilled.len(), runs);
        assert_eq!(spilled.metrics(), metrics + 1);
        // 62 blocks of 64 runs written: the tail holds the last 32 runs.
        assert_eq!(spilled.tail_start, 3968);
        for k in 0..spilled.metrics() {
            let (a, b) = (memory.column(k), spilled.column(k));
            assert_eq!(a.len(), runs);
            assert!(
                a.iter()
                    .zip(b.iter())
                    .all(|(x, y)| x.to_bits() == y.to_bits()),
                "column {k}"
            );
            for i in (0..runs).rev() {
                assert_eq!(memory.cell(i, k).to_bits(), spilled.cell(i, k).to_bits());
            }
        }
        // The extra column (stored column `metrics`, moved by the reorder) is absent before
        // run 333 and set from there.
        let extra = (0..spilled.metrics())
            .find(|&k| spilled.order[k] == metrics)
            .unwrap_or(usize::MAX);
        assert!(is_absent(spilled.cell(332, extra)));
        assert_eq!(spilled.cell(333, extra), -111.0);
        assert!(memory == spilled && spilled.clone() == memory);
        // Held in memory: the tail (one block of room per column) and the cached blocks.
        assert!(
            spilled.heap_bytes() < memory.heap_bytes() / 4,
            "{} vs {}",
            spilled.heap_bytes(),
            memory.heap_bytes()
        );
    }

    /// A block that cannot be written (here: the scratch file reopened read-only after three
    /// blocks) stays in memory with every block after it; the cells are the same.
    #[test]
    fn a_failed_write_keeps_the_cells_in_memory() {
        let (runs, metrics) = (500, 3);
        let mut memory = MetricCells::with_capacity(metrics, runs);
        let mut spilled = MetricCells::spilling(metrics, 50);
        let named = tempfile::NamedTempFile::new().unwrap();
        let writable = named.reopen().unwrap();
        if let Some(spill) = spilled.spill.as_mut() {
            spill.file = Mutex::new(writable);
        }
        for i in 0..runs {
            if i == 160 {
                let read_only = File::open(named.path()).unwrap();
                if let Some(spill) = spilled.spill.as_mut() {
                    spill.file = Mutex::new(read_only);
                }
            }
            let values = [i as f64, -(i as f64), 0.5 * i as f64];
            memory.push(&values);
            spilled.push(&values);
        }
        // Three blocks of 50 written; the write at run 200 failed: runs 150.. in memory.
        assert!(!spilled.writes);
        assert_eq!(spilled.tail_start, 150);
        assert_eq!(spilled.spill.as_ref().map(|s| s.blocks.len()), Some(3));
        assert!(memory == spilled);
        assert_eq!(spilled.cell(42, 1), -42.0);
        assert_eq!(spilled.cell(420, 2), 210.0);
    }

    #[test]
    fn a_small_table_keeps_its_cells_in_memory_and_a_large_one_spills() {
        let metrics = 150;
        let small = MetricCells::with_capacity(metrics, 1000);
        assert!(!small.writes);
        let large = MetricCells::with_capacity(metrics, 1_000_000);
        // 1 MiB blocks of 150 cells of 8 bytes: 873 runs a block.
        assert!(large.writes);
        assert_eq!(large.block_runs, 873);
    }
}
