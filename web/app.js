// The viewer's entry: picks the view for the address and keeps the token form.
import { setToken, token } from './api.js';
import { showMissionList } from './list.js';
import { showMissionForm } from './form.js';
import { showMission } from './mission.js';

function route(path) {
  const mission = path.match(/^\/ui\/missions\/(m[0-9]+)$/);
  if (mission) return (view) => showMission(view, mission[1]);
  if (path === '/ui/new') return showMissionForm;
  return showMissionList;
}

function keepToken() {
  const form = document.getElementById('token-form');
  const input = document.getElementById('token');
  input.value = token();
  form.hidden = !token();
  // The server asked for a token: show the field.
  document.addEventListener('plansim:unauthorized', () => { form.hidden = false; input.focus(); });
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    setToken(input.value.trim());
    location.reload();
  });
}

keepToken();
route(location.pathname)(document.getElementById('view'));
