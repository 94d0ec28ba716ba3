// MLRL Lab dashboard: polls the REST API, embeds the viser viewer and drives learning and tasks.
// It only talks to the server over HTTP (DESIGN §2), so everything here could also be done from a notebook.
"use strict";

const POLL_MS = 1000;
const TASK_POLL_MS = 500;

const $ = (id) => document.getElementById(id);
let lab = null; // the latest GET /api/lab body
let lessonScenario = null; // the scenario whose notes are shown
let taskRunning = false;

// The learning button's label and command by phase; the commands are the REST ones.
function learningAction(phase) {
  if (phase === "learning") return { label: "Pause learning", command: "pause" };
  if (phase === "paused") return { label: "Resume learning", command: "resume" };
  if (phase === "ready" || phase === "running_task") return { label: "Learning complete", command: null };
  return { label: "Start learning", command: "start" };
}

// A 4xx body names the field in {"detail": [...]} (validation) or {"detail": "text"}; show it to the person.
async function errorText(response) {
  try {
    const body = await response.json();
    if (Array.isArray(body.detail)) {
      return body.detail.map((d) => (d.loc ? `${d.loc.slice(1).join(".")}: ` : "") + d.msg).join("; ");
    }
    return body.detail || response.statusText;
  } catch {
    return `${response.status} ${response.statusText}`;
  }
}

async function api(method, path, body) {
  const response = await fetch(path, {
    method,
    headers: body ? { "Content-Type": "application/json" } : {},
    body: body ? JSON.stringify(body) : undefined,
  });
  if (!response.ok) throw new Error(await errorText(response));
  return response.json();
}

const fmt = (n) => (typeof n === "number" ? Math.round(n).toLocaleString("en-US") : "–");

function showLab(state) {
  const phase = state.phase || "unknown";
  const badge = $("phase");
  badge.dataset.phase = phase;
  badge.textContent = phase.replace("_", " ");
  $("scenario").textContent = `${state.scenario} · seed ${state.seed}`;
  const learning = state.learning || {};
  $("steps-done").textContent = fmt(learning.steps_done);
  $("steps-total").textContent = fmt(learning.steps_total);
  $("steps-per-s").textContent = fmt(learning.steps_per_s);
  $("level").textContent = learning.level ?? "–";
  const pct = learning.steps_total ? (100 * learning.steps_done) / learning.steps_total : 0;
  $("progress-fill").style.width = `${Math.min(100, pct).toFixed(1)}%`;
  document.querySelector(".progress").setAttribute("aria-valuenow", pct.toFixed(0));

  const action = learningAction(phase);
  const button = $("learning-button");
  button.textContent = action.label;
  button.disabled = !action.command || phase === "running_task" || phase === "crashed";
  // Tasks run on a built hierarchy: the button waits for the end of the learning stage.
  $("task-button").disabled = taskRunning || phase !== "ready" || !$("task-select").value;

  if (state.viewer_url) {
    const frame = $("viewer");
    if (frame.dataset.src !== state.viewer_url) {
      frame.dataset.src = state.viewer_url;
      frame.src = state.viewer_url;
      frame.addEventListener("load", () => ($("viewer-wait").hidden = true), { once: true });
    }
  }
  if (state.scenario !== lessonScenario) loadLesson(state.scenario);
}

async function refresh() {
  try {
    lab = await api("GET", "/api/lab");
    $("server-error").hidden = true;
    showLab(lab);
  } catch (error) {
    $("server-error").hidden = false;
    $("server-error").textContent = `Lab server unreachable: ${error.message}`;
  }
}

async function poll() {
  await refresh();
  setTimeout(poll, POLL_MS);
}

async function loadLesson(name) {
  lessonScenario = name;
  try {
    const scenarios = await api("GET", "/api/scenarios");
    const scenario = scenarios.find((s) => s.name === name);
    if (!scenario) return;
    $("lesson-heading").textContent = `${scenario.title} (${scenario.section})`;
    $("lesson-description").textContent = scenario.description;
    const select = $("task-select");
    select.replaceChildren();
    for (const task of scenario.tasks || []) select.append(new Option(task.title, task.name));
    select.disabled = !select.options.length;
    const list = $("lesson-tasks");
    list.replaceChildren();
    for (const task of scenario.tasks || []) {
      const item = document.createElement("li");
      const title = document.createElement("b");
      title.textContent = task.title;
      item.append(title, ` ${task.description}`);
      list.append(item);
    }
  } catch (error) {
    lessonScenario = null; // try again on the next poll
    $("lesson-description").textContent = `Could not load the lesson notes: ${error.message}`;
  }
}

function showTask(html) {
  $("task-result").innerHTML = html;
}

const escapeHtml = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);

function describeRun(run) {
  if (run.status === "failed") return `<span class="fail">Task failed:</span> ${escapeHtml(run.error || "unknown error")}`;
  if (run.status !== "done") return `Task <code>${escapeHtml(run.id)}</code> ${escapeHtml(run.status)}… watch the robot in the viewer.`;
  const episode = (run.episodes || [])[0];
  if (!episode) return "Task finished with no episode.";
  const seconds = (episode.steps / 30).toFixed(1); // one control step is 1/30 s
  const select = $("task-select");
  const title = escapeHtml([...select.options].find((o) => o.value === run.task)?.text || run.task);
  if (episode.success) {
    return `<span class="ok">Succeeded:</span> ${title} in ${fmt(episode.steps)} control steps (${seconds} s of robot time).`;
  }
  return episode.ended_by === "failure"
    ? `<span class="fail">Failed:</span> ${title}, its failure test held after ${fmt(episode.steps)} control steps (${seconds} s).`
    : `<span class="fail">Not done:</span> ${title}, time limit of ${fmt(episode.steps)} control steps reached.`;
}

async function followTask(id) {
  try {
    const run = await api("GET", `/api/tasks/${encodeURIComponent(id)}`);
    showTask(describeRun(run));
    if (run.status === "done" || run.status === "failed") {
      taskRunning = false;
      return;
    }
  } catch (error) {
    showTask(`<span class="fail">Lost track of task ${escapeHtml(id)}:</span> ${escapeHtml(error.message)}`);
    taskRunning = false;
    return;
  }
  setTimeout(() => followTask(id), TASK_POLL_MS);
}

async function runTask() {
  taskRunning = true;
  $("task-button").disabled = true;
  showTask("Starting the task…");
  const seed = Math.floor(Math.random() * 1_000_000);
  try {
    const task = $("task-select").value;
    const run = await api("POST", "/api/tasks", { task, episodes: 1, seed, realtime: true });
    $("task-result").dataset.taskId = run.id;
    showTask(describeRun(run));
    followTask(run.id);
  } catch (error) {
    taskRunning = false;
    showTask(`<span class="fail">The lab refused the task:</span> ${escapeHtml(error.message)}`);
  }
}

async function toggleLearning() {
  const action = learningAction(lab ? lab.phase : "idle");
  if (!action.command) return;
  $("learning-button").disabled = true;
  try {
    await api("POST", "/api/lab/learning", { command: action.command });
  } catch (error) {
    showTask(`<span class="fail">Learning ${action.command} refused:</span> ${escapeHtml(error.message)}`);
  }
  await refresh();
}

$("learning-button").addEventListener("click", toggleLearning);
$("task-button").addEventListener("click", runTask);
poll();
