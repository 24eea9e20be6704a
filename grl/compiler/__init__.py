"""compiler: network → step function. `link` resolves cells, flattens groups, gathers
accumulators, infers each node's type and shape and rejects what cannot run (undefined
signals, combinational loops, type clashes); `operators` gives each primitive's type
rule and inline Python; `generate` writes the step function as Python source, keeps it
printable and maps its lines back to the signals; `dot` draws the network."""
