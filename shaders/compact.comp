// Packs the draw lists (one workgroup). sweeps.comp leaves every record's command in
// draws[0, S) with its list in firstVertex (GPU_LIST_*). Here the records of each list are
// written, in record order, to the draw order (list after list), and each run of consecutive
// ones there with the same vertex count becomes one instanced command whose instances are
// their places in that order (the vertex shader finds its record there): a CPU device pays far
// more per command than per instance. The number of commands goes to the list's counter, which
// vkCmdDrawIndirectCount reads. Record order is kept within each list and instances are drawn
// in order: the target adds colours in draw order, so a packing by atomics would make images
// differ from run to run.
#version 460
#extension GL_GOOGLE_include_directive : require

#define BINDINGS_WRITE
#include "bindings.glsl"

layout(local_size_x = GPU_WORKGROUP_SIZE) in;

// Per invocation, for each list: the records [0] and commands [1] of its span, then where its
// first ones go (an exclusive scan over the invocations).
shared uint span_counts[2][3][GPU_WORKGROUP_SIZE];
shared uint list_first[3]; // where each list starts in the draw order

void store_command(uint l, uint at, uvec4 command)
{
    if (l == GPU_LIST_PIXEL) draws_pixel[at] = command;
    else draws[(l + 1u) * pc.sweep_count + at] = command;
}

// Exclusive scan of span_counts[what][l] in place; returns the total.
uint scan_counts(uint what, uint l)
{
    uint sum = 0u;
    for (uint k = 0u; k < GPU_WORKGROUP_SIZE; k++) {
        uint c = span_counts[what][l][k];
        span_counts[what][l][k] = sum;
        sum += c;
    }
    return sum;
}

void main()
{
    uint t = gl_LocalInvocationID.x, s = pc.sweep_count;
    uint span = (s + GPU_WORKGROUP_SIZE - 1u) / GPU_WORKGROUP_SIZE;
    uint first = min(t * span, s), last = min(first + span, s);
    // Instances a record draws: K blend steps or 1. Only records that draw them all join a
    // run, so that instance i of a command is step i % K of the record at place i / K.
    uint per = pc.mode == GPU_MODE_BLEND ? pc.blend_k : 1u;
    // Pass 1 counts, pass 2 writes. A record extends its list's open command when it has the
    // same vertex count and both draw all their instances.
    uvec3 records = uvec3(0u), commands = uvec3(0u);
    uvec4 open[3];
    for (uint pass = 0u; pass < 2u; pass++) {
        for (uint l = 0u; l < 3u; l++) open[l] = uvec4(0u);
        for (uint r = first; r < last; r++) {
            uvec4 a = texelFetch(draw_texels, int(r)); // what sweeps.comp wrote
            uint l = a.z;
            if (l >= 3u) continue;
            uint place = pass == 1u ? list_first[l] + records[l] : 0u;
            bool joins = open[l].y != 0u && open[l].x == a.x && a.y == per &&
                         open[l].y % per == 0u;
            records[l]++;
            if (joins) {
                open[l].y += a.y;
            } else {
                if (pass == 0u) {
                    commands[l]++;
                } else if (open[l].y != 0u) {
                    store_command(l, commands[l], open[l]);
                    commands[l]++;
                }
                open[l] = uvec4(a.x, a.y, 0u, place * per);
            }
            if (pass == 1u) draw_order[place] = r;
        }
        if (pass == 1u) {
            for (uint l = 0u; l < 3u; l++)
                if (open[l].y != 0u) store_command(l, commands[l], open[l]);
            break;
        }
        for (uint l = 0u; l < 3u; l++) {
            span_counts[0][l][t] = records[l];
            span_counts[1][l][t] = commands[l];
        }
        barrier();
        if (t == 0u) {
            uint at = 0u;
            for (uint l = 0u; l < 3u; l++) {
                list_first[l] = at;
                at += scan_counts(0u, l);
                counters[GPU_COUNTER_DRAWS + l] = scan_counts(1u, l);
            }
        }
        barrier();
        for (uint l = 0u; l < 3u; l++) {
            records[l] = span_counts[0][l][t];
            commands[l] = span_counts[1][l][t];
        }
    }
}
