// Packs the draw lists (one workgroup). sweeps.comp leaves every record's command in
// draws[0, S) with its list in firstVertex (GPU_LIST_*). Here each list's commands go, in
// record order, to the start of the list's range, and a run of consecutive records of one list
// with the same vertex count becomes one instanced command (the vertex shader finds its record
// from gl_InstanceIndex): a CPU device pays per command, an empty one included, far more than
// per instance. The number of commands goes to the list's counter, which
// vkCmdDrawIndirectCount reads. Record order is kept, instances being drawn in order: the
// target adds colours in draw order, so a packing by atomics would make images differ from run
// to run.
#version 460
#extension GL_GOOGLE_include_directive : require

#define BINDINGS_WRITE
#include "bindings.glsl"

layout(local_size_x = GPU_WORKGROUP_SIZE) in;

// Per invocation: how many commands of each list its span of records makes, then where they go.
shared uint span_commands[3][GPU_WORKGROUP_SIZE];

// Where list l's commands start in the draw buffers.
void store_command(uint l, uint at, uvec4 command)
{
    if (l == GPU_LIST_PIXEL) draws_pixel[at] = command;
    else draws[(l + 1u) * pc.sweep_count + at] = command;
}

void main()
{
    uint t = gl_LocalInvocationID.x, s = pc.sweep_count;
    uint span = (s + GPU_WORKGROUP_SIZE - 1u) / GPU_WORKGROUP_SIZE;
    uint first = min(t * span, s), last = min(first + span, s);
    // Pass 1 counts the commands, pass 2 writes them: a record opens a command unless it
    // continues the one before it (same list, same vertex count, the next instances).
    uvec3 at = uvec3(0u);
    for (uint pass = 0u; pass < 2u; pass++) {
        uvec4 open = uvec4(0u); // the command being grown; open.y = 0: none
        uint open_list = GPU_LIST_NONE;
        for (uint r = first; r <= last; r++) {
            uvec4 a = r < last ? draws[r] : uvec4(0u, 0u, GPU_LIST_NONE, 0u);
            bool joins = a.z != GPU_LIST_NONE && a.z == open_list && a.x == open.x &&
                         a.w == open.w + open.y;
            if (joins) {
                open.y += a.y;
                continue;
            }
            if (open_list != GPU_LIST_NONE) {
                if (pass == 1u) store_command(open_list, at[open_list], open);
                at[open_list]++;
            }
            open = uvec4(a.x, a.y, 0u, a.w);
            open_list = a.z;
        }
        if (pass == 1u) break;
        for (uint l = 0u; l < 3u; l++) span_commands[l][t] = at[l];
        barrier();
        if (t == 0u) {
            for (uint l = 0u; l < 3u; l++) {
                uint sum = 0u;
                for (uint k = 0u; k < GPU_WORKGROUP_SIZE; k++) {
                    uint c = span_commands[l][k];
                    span_commands[l][k] = sum;
                    sum += c;
                }
                counters[GPU_COUNTER_DRAWS + l] = sum;
            }
        }
        barrier();
        at = uvec3(span_commands[0][t], span_commands[1][t], span_commands[2][t]);
    }
}
